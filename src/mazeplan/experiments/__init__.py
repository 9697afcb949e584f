"""The paper's experiments and the report that shows them."""
