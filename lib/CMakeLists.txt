# Owned by the lib work; filled in by its issue.
