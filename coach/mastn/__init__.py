"""Multi-Agent Simple Temporal Networks: plans whose time points belong to agents.

* :class:`MASTN` and :class:`LocalView` -- the plan and what each agent holds (:mod:`coach.mastn.plan`);
* :class:`PlanExecutor` -- one agent's distributed execution over observations and
  messages (:mod:`coach.mastn.execute`);
* :func:`encode_plan` / :func:`decode_plan` -- the plan as coach-channel chunks
  (:mod:`coach.mastn.serial`);
* :func:`simulate` -- the executors run against simulated observation and a
  limited channel, without a world (:mod:`coach.mastn.simulate`).
"""

from coach.mastn.execute import ABORTED, DONE, RUNNING, Abort, PlanExecutor
from coach.mastn.plan import MASTN, LocalView, PlanError
from coach.mastn.serial import decode_plan, encode_plan, same_plan
from coach.mastn.simulate import Channel, Outcome, random_behaviour, simulate

__all__ = [
    "ABORTED", "DONE", "MASTN", "RUNNING", "Abort", "Channel", "LocalView", "Outcome",
    "PlanError", "PlanExecutor", "decode_plan", "encode_plan", "random_behaviour", "same_plan",
    "simulate",
]
