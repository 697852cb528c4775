"""Optimisation of a study (``awdcli tune``): Optuna searches variables set on every case of
the study, against objectives and constraints over its cases' metrics.

Layer above :mod:`awdcli.study`: every trial is an ordinary study run (cache, executors,
case files) in ``DIR/trials/<digest>/``; the search state is an Optuna study in
``DIR/tune.sqlite3``.
"""
