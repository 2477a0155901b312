"""Offline trajectory generation, one sub-package per robot.

- :mod:`smclab.planning.curves`: the shared minimum-jerk time scaling.
- :mod:`smclab.planning.exo`: the planar exo walker (Huang gait, planar leg IK, trunk pitch,
  the planned motion's ZMP).
- :mod:`smclab.planning.nao`: the NAO walk (footsteps, ZMP reference, LIPM preview control,
  swing feet, leg IK, the whole walk plan).
"""
