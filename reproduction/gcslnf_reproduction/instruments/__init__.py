"""What runs and experiments record around the algorithms: checkpoints to resume from, training diagnostics,
heatmaps of a learned distance, and the versions of the software a result was produced with."""
