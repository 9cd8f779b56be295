"""Opponent models and their recognition (study S3), free of any team.

* :mod:`coach.opponents.reach` -- how far a player runs and where a kicked
  ball goes, from the server's parameters;
* :mod:`coach.opponents.setplay` -- a set play as the models see it, and set
  plays read from rcg logs;
* :mod:`coach.opponents.models` -- five probabilistic movement models;
* :mod:`coach.opponents.recognition` -- the naive-Bayes posterior over them;
* :mod:`coach.opponents.synthetic` -- set plays of known truth and the
  recognition learning curve;
* :mod:`coach.opponents.formation` -- formations from logs, roles by the
  Hungarian algorithm;
* :mod:`coach.opponents.behaviour` -- behaviour classification from
  observation windows with a decision tree.
"""

from coach.opponents.formation import (
    Formation,
    RegionGrid,
    assign_roles,
    learn_formation,
    match_formations,
    own_frame,
)
from coach.opponents.models import (
    ChaseBall,
    FallBack,
    Hold,
    MarkNearest,
    MovementModel,
    PositionDistribution,
    ReturnToFormation,
    standard_models,
)
from coach.opponents.reach import PlayerDynamics, ball_path, kick_velocity
from coach.opponents.recognition import ModelPosterior, fit_pace, recognise
from coach.opponents.setplay import SetPlay, SetPlayError, set_plays_from_log

__all__ = [
    "Formation", "RegionGrid", "assign_roles", "learn_formation", "match_formations",
    "own_frame", "ChaseBall", "FallBack",
    "Hold", "MarkNearest", "MovementModel", "PositionDistribution", "ReturnToFormation",
    "standard_models", "PlayerDynamics", "ball_path", "kick_velocity", "ModelPosterior",
    "fit_pace", "recognise", "SetPlay", "SetPlayError", "set_plays_from_log",
]
