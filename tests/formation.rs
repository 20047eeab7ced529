//! Formation design and control (Vadali et al.): end-to-end tests (work in progress).
