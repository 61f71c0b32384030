//! The numerical tools every part of the library shares, one owner each: the clock of a uniformly
//! sampled trace and its time → index rules ([`sampling`]), bracketed root finding ([`roots`]),
//! Gauss–Legendre quadrature ([`quadrature`]), evenly spaced grids ([`grid`]), the sub-sample
//! position of a minimum ([`extremum`]), small dense linear systems ([`linear`]), least-squares
//! sine fits ([`sine_fit`]) and angles wrapped into one turn ([`angle`]).

pub mod angle;
pub mod extremum;
pub mod grid;
pub mod linear;
pub mod quadrature;
pub mod roots;
pub mod sampling;
pub mod sine_fit;
