# Owned by the host_tools/pil work; filled in by its issue.
