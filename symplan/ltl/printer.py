"""Printers (placeholder until the parser work lands)."""
def to_spot(f):
    return repr(f)
