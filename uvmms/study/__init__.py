"""Studies: parameter sweeps and Monte Carlo over a scenario, run on a Dask cluster
(docs/studies.md).

    from uvmms.study import load_study, run_study
    study = load_study("studies/bluerov2_added_mass.yaml")   # validated; errors name the field
    res = run_study(study, "results/study")                 # LocalCluster, one worker per core
    res = run_study(study, "results/study", scheduler="tcp://head:8786")   # an existing cluster
    res.rows                                                 # one dict per run; results.csv/.parquet
"""
__all__ = ["StudyFileError", "StudyInterrupted", "StudyResult", "load_study", "read_study", "run_study"]
_WHERE = {"StudyInterrupted": "execute", "StudyResult": "execute", "run_study": "execute",
          "StudyFileError": "spec", "load_study": "spec", "read_study": "spec"}


def __getattr__(name):  # imported when first used: `uvmms --help` does not load numpy and Dask
    if name in _WHERE:
        import importlib

        return getattr(importlib.import_module(f".{_WHERE[name]}", __name__), name)
    raise AttributeError(name)
