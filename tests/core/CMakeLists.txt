# Owned by the tests/core work; filled in by its issue.
