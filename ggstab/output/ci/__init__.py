"""CI integrations: GitHub annotations and summaries, JUnit XML, the margin and baseline gates."""
