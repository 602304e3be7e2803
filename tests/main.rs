//! shatter's acceptance gates: one integration-test binary (less linking on 2 cores).
//! Every test asserts physics against a reference with a stated tolerance, an
//! invariant, or the exact handling of bad input.

mod axisymmetric;
mod bad_input;
mod common;
mod damage;
mod disk;
mod faults;
mod flyer;
mod fragmentation;
mod fuzz;
mod hard_cases;
mod ladder;
mod nightly;
mod output_formats;
mod packages;
mod records;
mod report;
mod repository;
mod rings;
mod taylor;
mod three_d;
mod tube;
mod verification;
