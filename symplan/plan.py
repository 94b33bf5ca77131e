"""Front door (being written)."""

def plan(*args, **kwargs):
    raise NotImplementedError
