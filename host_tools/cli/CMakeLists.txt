# Owned by the host_tools/cli work; filled in by its issue.
