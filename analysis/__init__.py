"""Reading results (a `RunResult`): metrics, walker measures, figures, the linearised loop."""
