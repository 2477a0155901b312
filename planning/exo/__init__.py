"""Planning for the planar exo walker (exo paper).

- :mod:`~smclab.planning.exo.gait`: the Huang-style walking pattern and its joint references.
- :mod:`~smclab.planning.exo.gait_parameters`: the gait's parameters and their checks.
- :mod:`~smclab.planning.exo.foot_path`: one foot's piecewise path (flat, toe-off, swing,
  heel-down).
- :mod:`~smclab.planning.exo.leg_ik`: planar hip-knee-ankle leg IK/FK and the exo7 geometry.
- :mod:`~smclab.planning.exo.torso`: the trunk pitch reference.
- :mod:`~smclab.planning.exo.stability`: the planned motion's ZMP and its sagittal margin.
"""
