"""A law's C++ systems added flat into the closed loop's builder, behind the law's named ports.

A law's C++ form is a handful of Drake primitives. As a Diagram of its own it costs the
simulator one more level of nesting on every step (its exported ports, its events and its
context are one more layer to walk); added flat into the parent's builder it costs only its
systems. :class:`FlatBuilder` is the builder a law's assembly sees: it adds the systems to the
parent under a prefix and records the ports the assembly would export. :class:`LawPorts` is
the law's view on the parent diagram: its named ports, its systems, and the subsystem
contexts its state readers ask for, all from the parent's (root) context.
:func:`connect_law_input` and :func:`law_output_port` wire a law of either kind.
"""

__all__ = ["FlatBuilder", "LawPorts", "connect_law_input", "law_output_port"]


class FlatBuilder:
    """The parent ``builder`` as a law's assembly sees it: each system added as ``prefix +
    name``; ``ExportInput``, ``ConnectInput`` and ``ExportOutput`` record the law's ports
    (an input exported from ``None`` is one no system reads: it is declared, not wired)."""

    def __init__(self, builder, prefix):
        self._builder, self._prefix = builder, prefix
        self.systems, self.inputs, self.outputs = [], {}, {}

    def AddNamedSystem(self, name, system):
        """Add ``system`` to the parent builder as ``prefix + name``."""
        added = self._builder.AddNamedSystem(self._prefix + name, system)
        self.systems.append(added)
        return added

    def Connect(self, source, sink):
        """Connect two ports of systems of the parent builder."""
        self._builder.Connect(source, sink)

    def ExportInput(self, port, name):
        """Record ``port`` (or ``None``: nothing reads it) as the law's input ``name``."""
        self.inputs[name] = [] if port is None else [port]

    def ConnectInput(self, name, port):
        """Record ``port`` as one more sink of the law's input ``name``."""
        self.inputs[name].append(port)

    def ExportOutput(self, port, name):
        """Record ``port`` as the law's output ``name``."""
        self.outputs[name] = port


class _Port:
    """A law's named port on the parent diagram: ``Eval(root_context)`` gives its value."""

    def __init__(self, name, evaluate):
        self._name, self._evaluate = name, evaluate

    def get_name(self):
        """The port's name."""
        return self._name

    def Eval(self, context):
        """The port's value in the parent's (root) ``context``."""
        return self._evaluate(context)


def _evaluated(port):
    return lambda root: port.Eval(port.get_system().GetMyContextFromRoot(root))


class LawPorts:
    """Mixin: a law whose systems sit flat in the parent diagram, seen as one system.

    Its contexts are the parent's root context: :meth:`GetMyContextFromRoot` returns it, and
    :meth:`GetSubsystemContext` gives each of the law's systems its own context from it, so
    the readers of the law's state work unchanged. ``_take_ports(flat, name)`` stores what a
    :class:`FlatBuilder` recorded.
    """

    def _take_ports(self, flat, name):
        self._systems, self._inputs, self._outputs = flat.systems, flat.inputs, flat.outputs
        self._sources, self._name = {}, name

    def get_name(self):
        """The law's name in the parent diagram (the prefix of its systems' names)."""
        return self._name

    def GetSystems(self):
        """The law's systems, in the order they were added."""
        return list(self._systems)

    def HasInputPort(self, name):
        """Whether the law has an input port ``name``."""
        return name in self._inputs

    def HasOutputPort(self, name):
        """Whether the law has an output port ``name``."""
        return name in self._outputs

    def GetInputPort(self, name):
        """The input ``name``: its value is that of the output connected to it."""
        if name not in self._inputs:
            raise ValueError(f"{self._name} has no input port {name!r}; valid: "
                             f"{', '.join(self._inputs)}")
        return _Port(name, lambda root: _evaluated(self._sources[name])(root))

    def GetOutputPort(self, name):
        """The output ``name``."""
        if name not in self._outputs:
            raise ValueError(f"{self._name} has no output port {name!r}; valid: "
                             f"{', '.join(self._outputs)}")
        return _Port(name, _evaluated(self._outputs[name]))

    def connect_input(self, builder, source, name):
        """Connect ``source`` (an output port of the parent) to every system that reads the
        law's input ``name`` (none, for an input the law does not read)."""
        for sink in self._inputs[name]:
            builder.Connect(source, sink)
        self._sources[name] = source

    def GetMyContextFromRoot(self, root_context):
        """The law's context: the root context itself."""
        return root_context

    GetMyMutableContextFromRoot = GetMyContextFromRoot

    def GetSubsystemContext(self, system, root_context):
        """The context of one of the law's ``system`` in ``root_context``."""
        return system.GetMyContextFromRoot(root_context)

    def GetMutableSubsystemContext(self, system, root_context):
        """The mutable context of one of the law's ``system`` in ``root_context``."""
        return system.GetMyMutableContextFromRoot(root_context)

    def CalcForcedDiscreteVariableUpdate(self, context, discrete_state):
        """Refused: the law's discrete state is spread over the parent's; a tick by hand
        needs the law's Diagram form (its maker without ``builder``)."""
        raise ValueError(f"{self._name} is added flat into its parent diagram: step it by "
                         "hand in its Diagram form (its maker without builder=)")


def connect_law_input(builder, source, law, name):
    """Connect ``source`` to the input ``name`` of ``law`` (a system, or :class:`LawPorts`)."""
    if isinstance(law, LawPorts):
        law.connect_input(builder, source, name)
    else:
        builder.Connect(source, law.GetInputPort(name))


def law_output_port(law, name):
    """The output port ``name`` of ``law`` (a system, or :class:`LawPorts`) in the parent."""
    return law._outputs[name] if isinstance(law, LawPorts) else law.GetOutputPort(name)
