"""The NAO study's walk-quality and standing figures, drawn from its saved runs.

:func:`quality_figures` draws, into the study's folder, ``quality/ID_zmp_support.png`` and
``quality/ID_cop_soles.png`` (:mod:`smclab.analysis.nao_figures`) for the stock PD's and the
best TDE variant's (:func:`~smclab.experiments.report_nao_quality.best_tde`) runs of each plan
at carpet seed 0, ``start_stillness.png``
(:func:`smclab.experiments.nao_stand.start_figure`) from the standing-start runs
(:data:`~smclab.experiments.report_nao_standing.START_RUNS`, and ``STILL_RUNS`` where saved)
and ``stand_stillness.png``
(:func:`smclab.experiments.nao_stand.stand_figure`) from ``pd-stand`` and
:data:`~smclab.experiments.report_nao_standing.WHOLE_GYRO`, each where its ``run.npz`` was
saved.
"""

from smclab.experiments.report_nao_quality import best_tde
from smclab.experiments.report_nao_rows import PLANS, NaoRows
from smclab.experiments.report_nao_standing import START_RUNS, STILL_RUNS, WHOLE_GYRO

__all__ = ["quality_figures"]


def quality_figures(rows, folder):
    """Draw the figures (module doc) of the study's ``rows`` into ``folder``; returns the
    paths drawn."""
    from smclab.analysis.nao_figures import cop_sole_figure, zmp_support_figure
    from smclab.diagrams.result import RunResult
    from smclab.experiments.nao_stand import START_VARIANTS, STILL_START, stand_figure, start_figure
    from smclab.experiments.nao_tde import LABELS

    saved = {r["id"]: folder.parent / r["folder"] / "run.npz" for r in rows
             if r and r.get("folder") and r["seed"] is None}
    saved = {run_id: path for run_id, path in saved.items() if path.is_file()}
    best = best_tde(NaoRows(rows), [v for v in LABELS if v != "pd"])
    out = []
    for variant in ("pd", best) if best else ("pd",):
        for plan in PLANS:
            run_id = f"{variant}-{plan}"
            if run_id not in saved:
                continue
            result = RunResult.load(saved[run_id])
            (folder / "quality").mkdir(parents=True, exist_ok=True)
            out.append(zmp_support_figure(result, folder / "quality"
                                          / f"{run_id}_zmp_support.png")[0])
            out.append(cop_sole_figure(result, folder / "quality" / f"{run_id}_cop_soles.png")[0])
    if "pd-stand" in saved and WHOLE_GYRO in saved:
        runs = {"gyro terms taken whole by each leg": RunResult.load(saved[WHOLE_GYRO]),
                "gyro terms shared by the stance legs": RunResult.load(saved["pd-stand"])}
        out.append(stand_figure(runs, folder / "stand_stillness.png"))
    if all(run_id in saved for ids in START_RUNS.values() for run_id in ids):
        runs = {label: tuple(RunResult.load(saved[run_id]) for run_id in START_RUNS[keep])
                for label, keep in START_VARIANTS.items()}
        if all(run_id in saved for run_id in STILL_RUNS):
            runs[STILL_START] = tuple(RunResult.load(saved[run_id]) for run_id in STILL_RUNS)
        out.append(start_figure(runs, folder / "start_stillness.png"))
    return out
