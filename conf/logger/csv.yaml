# metrics.csv in the run folder, one row per training iteration (always written).
name: csv
