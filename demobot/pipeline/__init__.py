"""The demonstration pipeline (report sec. 3.1 and algorithm 1): demo folder -> processed-demo artifact."""
