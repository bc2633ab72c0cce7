"""The aircraft: its architecture as data and the model assembled from it."""
