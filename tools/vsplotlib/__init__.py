"""vsplot: figures from vibrosweep HDF5 files (sweep, trace and modal schemas).

One module per plot kind; each exposes HELP, add_arguments(parser) and run(args), and is listed
in cli.SUBCOMMANDS. h5schema reads and validates the documented files; common holds the shared
figure style, options and saving.
"""
