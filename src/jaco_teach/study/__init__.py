"""The study: session state machine, journal, bag/CSV export, analysis."""
