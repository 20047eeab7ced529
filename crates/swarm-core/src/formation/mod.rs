//! Formation design after Vadali et al. (mean elements, PCO initial conditions, fundamental
//! frequencies, frequency matching). Work in progress.
