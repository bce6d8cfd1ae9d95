"""reproduce-paper: regenerates the figures and stated numbers of Ervin & Wickert (2007) with vibrosweep.

jobs.py     what to run (grids, parameters) and the runner that calls the vibrosweep binary
measure.py  every number the paper states, measured from the HDF5 files the jobs wrote
figures.py  the pictures (vsplot's modules where they fit)
report.py   the table (Markdown and CSV) and the run log
"""
