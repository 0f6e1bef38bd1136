# Type stubs of the C++ extension lfgen._lfgen_rl (python/core/rl_module.cc): the pipeline's
# runs, which load libtorch; the package imports this module on their first use.
from typing import Any, Callable, Dict, List, Optional, Sequence, Union

from ._lfgen import TaskLike

def algorithms() -> List[Dict[str, Any]]: ...
# The same registration into this module's env registry (lfgen.register_env calls both).
def register_env(name: str, factory: Callable[[dict, int, dict], Any],
                 options: Dict[str, float] = ..., doc: str = "") -> None: ...

def train(spec: str, fidelity: str, *, task: Optional[TaskLike] = None,
          curriculum: Union[None, dict, Sequence[TaskLike]] = None, algo: str = "ppo",
          steps: int = 0, seed: int = 0, config: str = "", out: str = "", eval_every: int = 0,
          eval_episodes: int = 32, progress: bool = False) -> dict: ...
def optimize(spec: str, out: str, *, seed: int = 0, jobs: int = 1, config: str = "",
             algo: str = "ppo", candidates: Optional[int] = None, width: Optional[int] = None,
             depth: Optional[int] = None, source_steps: Optional[int] = None,
             target_steps: Optional[int] = None, baselines: bool = False,
             handcrafted: str = "", cost_model: str = "",
             hf_source_steps: Optional[int] = None, share_nodes: str = "",
             log: Union[bool, Callable[[str], Any]] = False) -> dict: ...
def experiment(config: str, out: str, *, jobs: int = 1, quiet: bool = True) -> dict: ...
def fidelity(spec: str, out: str, *, config: str = "", jobs: int = 1,
             quiet: bool = True, calibrate: str = "") -> dict: ...
