"""Tests of the fast solver core."""
