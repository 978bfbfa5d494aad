"""The simulator's parts: generated and PNG maps (World), the LiDAR, differential-drive motion.
Enough to drive pegnav.Navigator from a loop of your own (docs/python.md)."""

from ._pegnav.sim import World, Lidar, generate, load, integrate

__all__ = ["World", "Lidar", "generate", "load", "integrate"]
