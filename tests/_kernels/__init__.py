"""Every compiled kernel against its numpy twin, and both against references from outside the project."""
