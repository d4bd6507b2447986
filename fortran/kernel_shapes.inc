! Kernel shape functions w(q) and f(q) = w'(q)/q (see kernels.f90 for the
! normalisation). Included by the kernels module (the public versions) and by
! the interactions module, so that the pair loops can inline and vectorise them.
  elemental real(dp) function gaussian_w(q) result(w)
    real(dp), intent(in) :: q
    real(dp), parameter :: E_MINUS_4 = exp(-4.0_dp)
    ! exp(-q^2) minus its tangent in q^2 at q = 2: w(2) = w'(2) = 0
    w = merge(exp(-q * q) - E_MINUS_4 * (5.0_dp - q * q), 0.0_dp, q < 2.0_dp)
  end function gaussian_w

  elemental real(dp) function gaussian_f(q) result(f)
    real(dp), intent(in) :: q
    real(dp), parameter :: E_MINUS_4 = exp(-4.0_dp)
    f = merge(-2.0_dp * (exp(-q * q) - E_MINUS_4), 0.0_dp, q < 2.0_dp)
  end function gaussian_f

  elemental real(dp) function cubic_w(q) result(w)
    real(dp), intent(in) :: q
    real(dp) :: s
    s = max(0.0_dp, 2.0_dp - q)
    w = merge(1.0_dp - 1.5_dp * q * q + 0.75_dp * q * q * q, 0.25_dp * s * s * s, q <= 1.0_dp)
  end function cubic_w

  elemental real(dp) function cubic_f(q) result(f)
    real(dp), intent(in) :: q
    real(dp) :: s
    s = max(0.0_dp, 2.0_dp - q)
    ! max(q, 1) only guards the branch merge() discards for q < 1
    f = merge(-3.0_dp + 2.25_dp * q, -0.75_dp * s * s / max(q, 1.0_dp), q <= 1.0_dp)
  end function cubic_f

  elemental real(dp) function wendland_w(q) result(w)
    real(dp), intent(in) :: q
    real(dp) :: t
    t = max(0.0_dp, 1.0_dp - 0.5_dp * q)
    w = t * t * t * t * (2.0_dp * q + 1.0_dp)
  end function wendland_w

  elemental real(dp) function wendland_f(q) result(f)
    real(dp), intent(in) :: q
    real(dp) :: t
    t = max(0.0_dp, 1.0_dp - 0.5_dp * q)
    f = -5.0_dp * t * t * t
  end function wendland_f

  elemental real(dp) function quadratic_w(q) result(w)
    real(dp), intent(in) :: q
    real(dp) :: s
    s = max(0.0_dp, 2.0_dp - q)
    w = 0.25_dp * s * s
  end function quadratic_w

  elemental real(dp) function quadratic_f(q) result(f)
    real(dp), intent(in) :: q
    real(dp) :: s
    s = max(0.0_dp, 2.0_dp - q)
    ! w' = -s/2; the guard only keeps coincident particles (r = 0, so f r = 0) finite
    f = -0.5_dp * s / max(q, 1.0e-12_dp)
  end function quadratic_f
