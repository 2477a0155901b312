"""The gains a law runs with on a robot (a mixin of
:class:`~smclab.diagrams.robots.base.Robot`): its defaults (``robot.yaml``'s ``gains``), its
named presets (``presets``) and the gains class a law takes there."""

from smclab.diagrams.robots.data import preset_gains
from smclab.diagrams.scenario import gains_values
from smclab.systems.controllers.registry import get_law

__all__ = ["RobotGains"]


class RobotGains:
    """Gains lookups of a robot description. Reads ``self.data`` (its
    :class:`~smclab.diagrams.robots.data.RobotData`), ``self.name``, ``self.servo`` and the
    cache ``self._default_gains`` (``None`` until first read)."""

    @property
    def default_gains(self):
        """Law name -> this robot's default gains (``robot.yaml``'s ``gains``) for every law
        it names; a law it does not name gets its gains class's defaults."""
        if self._default_gains is None:
            self._default_gains = {law: self.gains_class(law).coerce(gains_values(values))
                                   for law, values in self.data.gains.items()}
        return self._default_gains

    @property
    def gain_presets(self):
        """The names of this robot's gain presets (``robot.yaml``'s ``presets``), sorted."""
        return tuple(sorted(self.data.presets))

    def gains(self, law_name, gains=None, preset=""):
        """The gains of law ``law_name`` on this robot: its default here (or its ``preset``),
        with overrides.

        ``gains`` is ``None``, a gains instance or a ``{name: value}`` dict applied to this
        robot's default (``ValueError`` names a bad field). ``preset`` (``""``: none) names
        one of :attr:`gain_presets`; its gains for the law, over the gains class's defaults,
        replace the robot's default. ``ValueError`` names an unknown preset, or a preset
        without the law.
        """
        gains_class = self.gains_class(law_name)
        if preset:
            base = gains_class.coerce(gains_values(preset_gains(self.data, preset, law_name,
                                                                self.name)))
        else:
            base = self.default_gains.get(law_name)
        return gains_class.coerce(gains, base=base)

    def gains_class(self, law_name):
        """The gains dataclass of ``law_name`` on this robot (a servo-form law on a servo robot
        takes the servo's gains)."""
        law = get_law(law_name)
        if self.servo is not None and law.servo_form:
            return type(self.servo)
        return law.gains
