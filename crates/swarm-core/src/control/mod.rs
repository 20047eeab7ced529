//! Formation control after Vadali et al. (modified HCW, feed-forward, fuel balancing, LQR with an
//! averaging filter). Work in progress.
