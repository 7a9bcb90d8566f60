// The axis labels the figures share.

// The x label of every figure against the rate.
export const OMEGA_AXIS = 'Ω̄ = Ωb/2V (non-dimensional)';

// CL and CD are in wind axes; the rest are body axes about the moment reference.
export const inWindAxes = (coef) => coef === 'CL' || coef === 'CD';
