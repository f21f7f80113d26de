"""Parameter sweeps (``simcontact sweep``) and their collection into one Dataset
(``simcontact collect``)."""

from .collect import collect, summarize
from .naming import run_filename, run_stem, value_token
from .runner import Sweep, SweepError, SweepRun, dask_client, execute, expand, parse_param, plan_sweep, run_one

__all__ = ["Sweep", "SweepError", "SweepRun", "collect", "dask_client", "execute", "expand", "parse_param",
           "plan_sweep", "run_filename", "run_one", "run_stem", "summarize", "value_token"]
