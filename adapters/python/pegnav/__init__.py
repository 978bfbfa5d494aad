"""pegnav from Python: the Navigator, the training environment (Env, VectorEnv) and the
simulator's parts (pegnav.sim). The C++ core does the work; see docs/python.md."""

from ._pegnav import (Error, Navigator, StepResult, Env, VectorEnv, plugins, plugin_search_path,
                      set_log_handler)
from . import sim

__all__ = ["Error", "Navigator", "StepResult", "Env", "VectorEnv", "plugins",
           "plugin_search_path", "set_log_handler", "sim"]
