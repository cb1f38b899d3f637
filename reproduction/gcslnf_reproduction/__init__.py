"""The paper's experiments: its result tables (``tables``)."""
