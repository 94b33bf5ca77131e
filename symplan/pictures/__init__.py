"""Pictures of road networks and plans (matplotlib, imported only when a picture is drawn)."""

from .network import draw_network, save_network_picture

__all__ = ["draw_network", "save_network_picture"]
