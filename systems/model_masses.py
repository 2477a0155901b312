"""The masses of a nominal model's plant, changed in its own context (deliberate model errors).

:class:`ModelMasses` gives :class:`~smclab.systems.inverse_dynamics.NominalModel` its mass
edits (every body scaled, or named bodies set), each recorded in ``default_parameters`` (the
C++ feed-forward reads the plant's default parameters, so it needs to know);
:func:`set_body_masses` sets named bodies' masses in any plant context.
"""

import difflib

import numpy as np
from pydrake.multibody.tree import BodyIndex, SpatialInertia

__all__ = ["ModelMasses", "set_body_masses"]


class ModelMasses:
    """Mixin of :class:`~smclab.systems.inverse_dynamics.NominalModel`: its masses changed in
    its own context. Reads ``self.plant`` and ``self.context`` and clears
    ``self.default_parameters`` once a mass differs from the plant's default."""

    def scale_masses(self, factor):
        """Scale every body's mass (and so its rotational inertia) by ``factor`` in the
        model's own context: a deliberate model error, e.g. ``1.2`` for every segment 20 %
        heavier than the plant the controller drives (same centres of mass and geometry).

        Returns the model, for chaining.
        """
        factor = float(factor)
        if not (np.isfinite(factor) and factor > 0):
            raise ValueError(f"mass factor must be finite and > 0, got {factor!r}")
        self.default_parameters = self.default_parameters and factor == 1.0
        for i in range(self.plant.num_bodies()):
            body = self.plant.get_body(BodyIndex(i))
            M = body.CalcSpatialInertiaInBodyFrame(self.context)
            if M.get_mass() > 0:
                body.SetSpatialInertiaInBodyFrame(self.context, SpatialInertia(
                    M.get_mass() * factor, M.get_com(), M.get_unit_inertia()))
        return self

    def set_masses(self, masses):
        """Give each body of ``masses`` (``{name: kg}``) that mass in the model's own context,
        its centre of mass and unit inertia kept (so its rotational inertia scales alike).

        Returns the model, for chaining.
        """
        set_body_masses(self.plant, self.context, masses)
        self.default_parameters = self.default_parameters and not masses
        return self


def set_body_masses(plant, context, masses):
    """Set each body of ``masses`` (``{name: kg}``) of ``plant`` to that mass in ``context``
    (its unit inertia kept); ``ValueError`` for a body ``plant`` does not have."""
    for name, mass in masses.items():
        if not plant.HasBodyNamed(name):
            bodies = [plant.get_body(BodyIndex(i)).name() for i in range(plant.num_bodies())]
            near = difflib.get_close_matches(name, bodies, n=1)
            hint = f" (did you mean {near[0]!r}?)" if near else ""
            raise ValueError(f"masses: the robot has no body {name!r}{hint}")
        plant.GetBodyByName(name).SetMass(context, float(mass))
