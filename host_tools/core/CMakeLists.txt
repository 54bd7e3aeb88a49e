# Owned by the host_tools/core work; filled in by its issue.
