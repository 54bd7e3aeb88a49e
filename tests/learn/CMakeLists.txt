# Owned by the tests/learn work; filled in by its issue.
