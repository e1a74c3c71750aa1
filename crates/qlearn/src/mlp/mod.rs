//! QCON and the competitive multilayer perceptron (sections 4 and 5). Filled in by the
//! "Neural" issue.
