# Owned by the tests/envs work; filled in by its issue.
