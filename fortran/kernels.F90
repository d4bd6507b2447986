!> 2D smoothing kernels, all with support q = r/h <= 2.
!>
!> Each kernel is split into a shape and a normalisation so that the pair loops
!> multiply the constants once per particle, not once per pair:
!>     W(r)        = alpha_D(h)         * w(q)
!>     grad_a W_ab = alpha_D(h) / h**2  * f(q) * r_ab        (f = w'(q)/q)
!> The shapes are branch-free (merge/max) so the compiler can vectorise the
!> loops that call them; each returns exactly 0 for q >= 2.
!>
!> The Gaussian is made compact at q = 2 by subtracting the tangent of exp(-q^2)
!> there (as a function of q^2): w = exp(-q^2) - e^-4 (5 - q^2), so that both w and
!> w' vanish at q = 2. Merely cutting it would leave a jump in W (e^-4 of its peak)
!> and in W', which costs the lattice first moment 7% (sum V x dW/dx = -0.93, so
!> pressure gradients 7% weak) and keeps still water restless; this form gives
!> -1 within 1.3% for h >= 1.41 dx. alpha_D = 1 / (pi h^2 (1 - 13 e^-4)) makes
!> int W = 1 (docs/equations.md, "Kernels").
!>
!> The quadratic (Johnson, Stryk & Beissel 1996; SPHysics's kernel 2) is
!> w = (2 - q)^2 / 4 with alpha_D = 3 / (2 pi h^2): its gradient does not vanish at
!> q = 0 (a cusp), so f = w'/q grows as 1/q there while f r stays bounded.
module kernels
  use kinds, only: dp, pi
  use layout, only: KERNEL_GAUSSIAN, KERNEL_CUBIC, KERNEL_WENDLAND, KERNEL_QUADRATIC   ! codes: python/sphflume/layout.py
  implicit none
  private
  public :: KERNEL_GAUSSIAN, KERNEL_CUBIC, KERNEL_WENDLAND, KERNEL_QUADRATIC
  public :: kernel_alpha, kernel_w, kernel_f
  public :: gaussian_w, gaussian_f, cubic_w, cubic_f, wendland_w, wendland_f, quadratic_w, quadratic_f

  !> int over the plane of exp(-q^2) - e^-4 (5 - q^2), q < 2, divided by pi h^2
  real(dp), parameter :: GAUSSIAN_COMPACT_MASS = 1.0_dp - 13.0_dp * exp(-4.0_dp)

contains

  !> Normalisation alpha_D for a kernel id and smoothing length h (2D).
  pure real(dp) function kernel_alpha(kernel, h) result(alpha)
    integer, intent(in) :: kernel
    real(dp), intent(in) :: h
    select case (kernel)
    case (KERNEL_GAUSSIAN)
      alpha = 1.0_dp / (pi * h * h * GAUSSIAN_COMPACT_MASS)
    case (KERNEL_CUBIC)
      alpha = 10.0_dp / (7.0_dp * pi * h * h)
    case (KERNEL_WENDLAND)
      alpha = 7.0_dp / (4.0_dp * pi * h * h)
    case (KERNEL_QUADRATIC)
      alpha = 3.0_dp / (2.0_dp * pi * h * h)
    case default
      alpha = 0.0_dp
    end select
  end function kernel_alpha

  !> Shape w(q) for a kernel id (used outside hot loops: tests, set-up).
  elemental real(dp) function kernel_w(kernel, q) result(w)
    integer, intent(in) :: kernel
    real(dp), intent(in) :: q
    select case (kernel)
    case (KERNEL_GAUSSIAN)
      w = gaussian_w(q)
    case (KERNEL_CUBIC)
      w = cubic_w(q)
    case (KERNEL_WENDLAND)
      w = wendland_w(q)
    case (KERNEL_QUADRATIC)
      w = quadratic_w(q)
    case default
      w = 0.0_dp
    end select
  end function kernel_w

  !> Gradient shape f(q) = w'(q)/q for a kernel id.
  elemental real(dp) function kernel_f(kernel, q) result(f)
    integer, intent(in) :: kernel
    real(dp), intent(in) :: q
    select case (kernel)
    case (KERNEL_GAUSSIAN)
      f = gaussian_f(q)
    case (KERNEL_CUBIC)
      f = cubic_f(q)
    case (KERNEL_WENDLAND)
      f = wendland_f(q)
    case (KERNEL_QUADRATIC)
      f = quadratic_f(q)
    case default
      f = 0.0_dp
    end select
  end function kernel_f

#include "kernel_shapes.inc"

end module kernels
