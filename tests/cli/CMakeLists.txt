# Owned by the tests/cli work; filled in by its issue.
