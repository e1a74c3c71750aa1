//! Look-up-table Q-learning and its enhancements (section 3). Filled in by the "Tabular" issue.
