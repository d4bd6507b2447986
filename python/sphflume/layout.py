"""The calling convention shared with the Fortran core (fortran/params.f90 and
fortran/stepper.f90). Indices are 0-based here, 1-based there."""

# real parameters (rp)
R_H, R_DX, R_MASS, R_RHO0, R_C0, R_GAMMA, R_GX, R_GZ, R_ALPHA, R_NU0 = range(10)
R_XSPH_EPS, R_CFL, R_SWL_Z, R_KPERP, R_XMIN, R_XMAX, R_ZMIN, R_ZMAX = range(10, 18)
R_SKIN, R_DT_MIN, R_ETA2, R_SWL_DEPTH, R_MK_COEF, R_DT_MAX, R_DELTA, R_WALL_VISC = range(18, 26)
R_PADDLE_STROKE, R_PADDLE_OMEGA, R_PADDLE_RAMP, R_HINGE_X, R_HINGE_Z, R_DAMP_X0, R_DAMP_X1, R_DAMP_RATE = range(26, 34)
R_ABSORB_GAIN, R_ABSORB_CU, R_ABSORB_CX, R_ABSORB_TWO_COS, R_ABSORB_GAP, R_ABSORB_TAU = range(34, 40)
N_REAL = 40

# integer parameters (ip)
(I_KERNEL, I_VISC, I_BC, I_XSPH, I_SHEPARD, I_MAX_OUT, I_TENSILE, I_KGC, I_PADDLE, I_ABSORB, I_FILTER,
 I_DBC_EVERY, I_SCHEME, I_WALL_GHOSTS) = range(14)
N_INT = 14
PADDLE_TYPES = {"none": 0, "piston": 1, "flap": 2, "flap_offset": 2}

KERNELS = {"gaussian": 1, "cubic": 2, "wendland": 3}
VISCOSITIES = {"artificial": 1, "laminar": 2}
BOUNDARIES = {"dbc": 1, "repulsive": 2}
DENSITY_FILTERS = {"shepard": 1, "mls": 2}
SCHEMES = {"symplectic": 1, "predictor_corrector": 2, "verlet": 3}   # "none": period ip[I_SHEPARD] = 0

# fluid state columns
FX, FZ, FU, FW, FRHO = range(5)
N_FLUID_COLS = 5
# boundary state columns
BX, BZ, BU, BW, BRHO, BNX, BNZ, BTX, BTZ, BDB, BX0, BZ0, BNX0, BNZ0, BMOVE = range(15)
N_BOUNDARY_COLS = 15

# floating-body state columns (fortran/bodies.f90): position of the centre of mass,
# angle, velocities, mass [kg/m], moment of inertia [kg m], degree-of-freedom flags
# (1 on, 0 off) and the fluid force and moment at the last rate evaluation
(YX, YZ, YTH, YU, YW, YOM, YMASS, YINERTIA, YSURGE, YHEAVE, YPITCH, YFX, YFZ, YMOM) = range(14)
N_BODY_COLS = 14
DOFS = ("surge", "heave", "pitch")

# paddle state (advance() argument ps): correction displacement and velocity of an
# absorbing paddle at the still-water level, the surface it last measured and that
# surface's running mean
PS_XC, PS_UC, PS_ETA, PS_ETA_MEAN = range(4)
N_PADDLE_STATE = 4

# advance() status codes
STATUS_DONE, STATUS_MAX_STEPS, STATUS_NONFINITE, STATUS_DT_COLLAPSE, STATUS_LOST = range(5)

# info(:) returned by advance()
(INFO_DT_F, INFO_DT_CV, INFO_NOUT, INFO_VMAX, INFO_BAD_ID, INFO_BAD_X, INFO_BAD_Z, INFO_BAD_T,
 INFO_DT_NEXT, INFO_NACT, INFO_SHEPARD, INFO_DT_SKIN) = range(12)
N_INFO = 12

# particle kinds in output files
KIND_FLUID, KIND_WALL, KIND_PADDLE, KIND_BODY, KIND_GHOST = 0, 1, 2, 3, 4
