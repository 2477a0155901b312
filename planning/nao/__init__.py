"""Planning for the NAO walk: footsteps -> ZMP reference -> preview-control CoM -> feet -> IK.

- :mod:`~smclab.planning.nao.footsteps`: footstep plans and their timing.
- :mod:`~smclab.planning.nao.zmp_reference`: the ZMP reference and the soles' support polygon.
- :mod:`~smclab.planning.nao.preview`: 3-D LIPM ZMP preview control (Kajita 2003).
- :mod:`~smclab.planning.nao.swing`: the feet trajectories.
- :mod:`~smclab.planning.nao.ik`: analytic leg IK for a level torso and flat feet.
- :mod:`~smclab.planning.nao.walk`: the whole walk plan and its ZMP margins.
"""
