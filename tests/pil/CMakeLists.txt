# Owned by the tests/pil work; filled in by its issue.
