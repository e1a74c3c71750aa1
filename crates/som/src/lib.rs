//! A no_std Kohonen self-organising map and Q-KOHON (the paper's section 6). Filled in by the
//! "Neural" issue.
#![no_std]
#![warn(missing_docs)]
