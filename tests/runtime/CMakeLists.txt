# Owned by the tests/runtime work; filled in by its issue.
