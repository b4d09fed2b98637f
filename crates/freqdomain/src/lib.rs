//! Frequency-domain LCO prediction (thesis chapter 4, App. C).
//!
//! Will hold: the classic freeplay describing function (Eq. 16) and the equivalent
//! linearization technique (§4.1.2), HB3 with Newton continuation (§4.2.1, Eq. 17–19) and the
//! iterative ELT for freeplay with friction (§4.2.2, Eq. 20).
