"""Verification (being written)."""

def verify(*args, **kwargs):
    raise NotImplementedError
