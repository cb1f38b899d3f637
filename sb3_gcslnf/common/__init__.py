"""Pieces shared by every algorithm: the episode buffer, distance functions, policies and checks."""
