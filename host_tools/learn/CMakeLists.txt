# Owned by the host_tools/learn work; filled in by its issue.
