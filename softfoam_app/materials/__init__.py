"""Material energies: small pure functions of (F, phi, parameters) returning UFL."""
