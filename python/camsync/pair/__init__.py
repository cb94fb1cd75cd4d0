"""The pair pipeline: options, the prepared pair, the strategies (global search, the paper's
iterative walk), track matching, refinement, periodic-motion aliases, and the result."""
