# Owned by the tests/gp work; filled in by its issue.
