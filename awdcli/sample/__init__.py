"""Sampled studies: parameter distributions over the cases of a study matrix, their
uncertainty (percentiles, probabilities of passing criteria, rating robustness), Sobol'
sensitivity indices and mobility maps (docs/uncertainty.md).

The sample is a layer above :mod:`awdcli.study`: it turns a study's ``sample`` block into
ordinary cases (one matrix key ``sample`` holding the row of the design) that the study
engine, cache and executors run unchanged, and evaluates the stored results afterwards.
"""
