! The dummy arguments of every rate loop (interact_main.inc, interact_gather.inc), in the
! order of MAIN_DUMMIES (generate_interactions.py), which the dispatch's MAIN_CALL fills
! from the views. Explicit shapes, so that the loops may assume no two arrays alias. The
! symmetric loops ignore l11/l12/l22 (no kernel correction), the gathering loop ignores work.
    type(grid_t), intent(in) :: g
    type(sim_params), intent(in) :: prm
    integer, intent(in) :: nact, nf, nb
    real(dp), intent(in), dimension(nf) :: xf, zf, uf, wf, rhof, pof, csf, tnf
    integer, intent(in) :: cellf(nf), cstf(0:g%ncell + 1), cstb(0:g%ncell + 1)
    real(dp), intent(in), dimension(nb) :: xb, zb, ub, wb, rhob, pob, csb, tnb, nxb, nzb, txb, tzb, dbb
    integer, intent(in) :: hrows(nf), hfirst(HALF_ROWS, nf), hlast(HALF_ROWS, nf)
    real(dp), intent(in), dimension(nf) :: l11, l12, l22
    integer, intent(in) :: nwork
    real(dp), intent(inout) :: work(nf, NACC, nwork)
    real(dp), intent(out), dimension(nf) :: ax, az, drho, mumax, xsx, xsz
