! SPDX-License-Identifier: BSD-3-Clause
! l1spline: Fortran 2003 bindings (iso_c_binding) for the core calls of the C
! library: functional and parametric fits, curves (fit, evaluate, free) and
! status messages. The contract is the C header's (include/l1spline/l1spline.h):
! these procedures only translate arguments.
!
! Layout: a C row-major n x d array is, in the same memory, the Fortran array
! p(d, n): point i is the column p(:, i). Hence
!   functional data    x(n), y(m, n)
!   points             p(d, n)
!   fit derivatives    deriv(d, n, K): deriv(c, i, j) is D^j of coordinate c
!                      at point i (also with drop_duplicates: rows i <= points)
!   curve evaluation   out(d, 0:nderiv, count): out(c, j, k) is derivative j
!                      of coordinate c at t(k)
! Array shapes are checked before the C library is called; a mismatch returns
! L1S_ERR_ARG. Indices that the library reports (report%index, bad_index) are
! 0-based, as in C: add 1 for a Fortran index.
! Statuses are the C enum's values (integer(c_int)); L1S_OK is 0.
module l1spline
    use, intrinsic :: iso_c_binding, only: c_char, c_double, c_int, c_long, c_null_ptr, &
                                           c_ptr, c_size_t, c_associated, c_f_pointer, c_loc
    implicit none
    private

    ! enum l1s_status
    enum, bind(c)
        enumerator :: L1S_OK = 0, L1S_ERR_NULL, L1S_ERR_TOO_FEW, L1S_ERR_DIM, L1S_ERR_ORDER, &
                      L1S_ERR_NOT_FINITE, L1S_ERR_NOT_INCREASING, L1S_ERR_DUPLICATE, &
                      L1S_ERR_PERIOD, L1S_ERR_OVERFLOW, L1S_ERR_NOMEM, L1S_ERR_DOMAIN, &
                      L1S_ERR_ARG, L1S_ERR_CALLBACK, L1S_ERR_STATE, L1S_ERR_THREAD, &
                      L1S_ERR_SOLVER, L1S_ERR_UNSUPPORTED
    end enum
    ! enum l1s_frame
    enum, bind(c)
        enumerator :: L1S_FRAME_LOCAL = 0, L1S_FRAME_AXES = 1
    end enum
    ! enum l1s_engine
    enum, bind(c)
        enumerator :: L1S_ENGINE_AUTO = 0, L1S_ENGINE_SERIAL = 1, L1S_ENGINE_BATCH = 2, &
                      L1S_ENGINE_PIPELINE = 3
    end enum
    ! enum l1s_param
    enum, bind(c)
        enumerator :: L1S_PARAM_CHORDAL = 0, L1S_PARAM_CENTRIPETAL = 1, L1S_PARAM_UNIFORM = 2
    end enum
    ! enum l1s_gaps
    enum, bind(c)
        enumerator :: L1S_GAPS_NONE = 0, L1S_GAPS_NAN = 1, L1S_GAPS_DISTANCE = 2
    end enum
    integer(c_int), parameter :: L1S_MAX_ORDER = 16

    public :: L1S_OK, L1S_ERR_NULL, L1S_ERR_TOO_FEW, L1S_ERR_DIM, L1S_ERR_ORDER, &
              L1S_ERR_NOT_FINITE, L1S_ERR_NOT_INCREASING, L1S_ERR_DUPLICATE, L1S_ERR_PERIOD, &
              L1S_ERR_OVERFLOW, L1S_ERR_NOMEM, L1S_ERR_DOMAIN, L1S_ERR_ARG, L1S_ERR_CALLBACK, &
              L1S_ERR_STATE, L1S_ERR_THREAD, L1S_ERR_SOLVER, L1S_ERR_UNSUPPORTED
    public :: L1S_FRAME_LOCAL, L1S_FRAME_AXES
    public :: L1S_ENGINE_AUTO, L1S_ENGINE_SERIAL, L1S_ENGINE_BATCH, L1S_ENGINE_PIPELINE
    public :: L1S_PARAM_CHORDAL, L1S_PARAM_CENTRIPETAL, L1S_PARAM_UNIFORM
    public :: L1S_GAPS_NONE, L1S_GAPS_NAN, L1S_GAPS_DISTANCE
    public :: L1S_MAX_ORDER

    ! struct l1s_options: initialise with l1s_options_init, then set fields.
    ! This type and l1s_report mirror the header's structs field by field
    ! (the test of the example catches a layout that drifts): keep in step.
    type, bind(c), public :: l1s_options
        integer(c_size_t) :: struct_size
        integer(c_int) :: order
        integer(c_int) :: closed
        integer(c_int) :: frame
        integer(c_int) :: drop_duplicates
        integer(c_int) :: engine
        integer(c_int) :: threads
        integer(c_size_t) :: chunk
        integer(c_int) :: pin
        integer(c_int) :: param
        real(c_double) :: corner_angle
        integer(c_int) :: gaps
        real(c_double) :: gap_distance
    end type l1s_options

    ! struct l1s_report (index and column are 0-based).
    type, bind(c), public :: l1s_report
        integer(c_size_t) :: index
        integer(c_size_t) :: column
        integer(c_size_t) :: points
        integer(c_size_t) :: dropped
    end type l1s_report

    ! An immutable curve; free it with l1s_curve_free.
    type, public :: l1s_curve
        private
        type(c_ptr) :: handle = c_null_ptr
    end type l1s_curve

    public :: l1s_version_string, l1s_status_message, l1s_options_init
    public :: l1s_fit_functional, l1s_fit_curve
    public :: l1s_curve_fit, l1s_curve_fit_functional, l1s_curve_free, l1s_curve_eval
    public :: l1s_curve_knots, l1s_curve_dim, l1s_curve_order, l1s_curve_closed
    public :: l1s_curve_start, l1s_curve_end, l1s_curve_length

    interface
        function c_strlen(s) bind(c, name='strlen') result(n)
            import :: c_ptr, c_size_t
            type(c_ptr), value :: s
            integer(c_size_t) :: n
        end function c_strlen

        function c_version_string() bind(c, name='l1s_version_string') result(s)
            import :: c_ptr
            type(c_ptr) :: s
        end function c_version_string

        function c_status_message(status) bind(c, name='l1s_status_message') result(s)
            import :: c_int, c_ptr
            integer(c_int), value :: status
            type(c_ptr) :: s
        end function c_status_message

        subroutine c_options_init(options) bind(c, name='l1s_options_init')
            import :: l1s_options
            type(l1s_options), intent(out) :: options
        end subroutine c_options_init

        function c_fit_functional(n, m, x, y, options, deriv, report) &
            bind(c, name='l1s_fit_functional') result(status)
            import :: c_int, c_size_t, c_double, l1s_options, l1s_report
            integer(c_size_t), value :: n, m
            real(c_double), intent(in) :: x(*), y(*)
            type(l1s_options), intent(in) :: options
            real(c_double), intent(inout) :: deriv(*)
            type(l1s_report), intent(out) :: report
            integer(c_int) :: status
        end function c_fit_functional

        function c_fit_curve(n, d, points, u, options, u_out, deriv, report) &
            bind(c, name='l1s_fit_curve') result(status)
            import :: c_int, c_size_t, c_double, c_ptr, l1s_options, l1s_report
            integer(c_size_t), value :: n, d
            real(c_double), intent(in) :: points(*)
            type(c_ptr), value :: u
            type(l1s_options), intent(in) :: options
            real(c_double), intent(inout) :: u_out(*), deriv(*)
            type(l1s_report), intent(out) :: report
            integer(c_int) :: status
        end function c_fit_curve

        function c_curve_fit(out, n, d, points, u, options, report) &
            bind(c, name='l1s_curve_fit') result(status)
            import :: c_int, c_size_t, c_double, c_ptr, l1s_options, l1s_report
            type(c_ptr), intent(out) :: out
            integer(c_size_t), value :: n, d
            real(c_double), intent(in) :: points(*)
            type(c_ptr), value :: u
            type(l1s_options), intent(in) :: options
            type(l1s_report), intent(out) :: report
            integer(c_int) :: status
        end function c_curve_fit

        function c_curve_fit_functional(out, n, m, x, y, options, report) &
            bind(c, name='l1s_curve_fit_functional') result(status)
            import :: c_int, c_size_t, c_double, c_ptr, l1s_options, l1s_report
            type(c_ptr), intent(out) :: out
            integer(c_size_t), value :: n, m
            real(c_double), intent(in) :: x(*), y(*)
            type(l1s_options), intent(in) :: options
            type(l1s_report), intent(out) :: report
            integer(c_int) :: status
        end function c_curve_fit_functional

        subroutine c_curve_free(curve) bind(c, name='l1s_curve_free')
            import :: c_ptr
            type(c_ptr), value :: curve
        end subroutine c_curve_free

        function c_curve_eval(curve, count, t, nderiv, out, bad_index) &
            bind(c, name='l1s_curve_eval') result(status)
            import :: c_int, c_size_t, c_double, c_ptr
            type(c_ptr), value :: curve
            integer(c_size_t), value :: count
            real(c_double), intent(in) :: t(*)
            integer(c_int), value :: nderiv
            real(c_double), intent(inout) :: out(*)
            integer(c_size_t), intent(out) :: bad_index
            integer(c_int) :: status
        end function c_curve_eval

        function c_curve_size(curve) bind(c, name='l1s_curve_knots') result(n)
            import :: c_ptr, c_size_t
            type(c_ptr), value :: curve
            integer(c_size_t) :: n
        end function c_curve_size

        function c_curve_dim(curve) bind(c, name='l1s_curve_dim') result(n)
            import :: c_ptr, c_size_t
            type(c_ptr), value :: curve
            integer(c_size_t) :: n
        end function c_curve_dim

        function c_curve_order(curve) bind(c, name='l1s_curve_order') result(k)
            import :: c_ptr, c_int
            type(c_ptr), value :: curve
            integer(c_int) :: k
        end function c_curve_order

        function c_curve_closed(curve) bind(c, name='l1s_curve_closed') result(k)
            import :: c_ptr, c_int
            type(c_ptr), value :: curve
            integer(c_int) :: k
        end function c_curve_closed

        function c_curve_start(curve) bind(c, name='l1s_curve_start') result(t)
            import :: c_ptr, c_double
            type(c_ptr), value :: curve
            real(c_double) :: t
        end function c_curve_start

        function c_curve_end(curve) bind(c, name='l1s_curve_end') result(t)
            import :: c_ptr, c_double
            type(c_ptr), value :: curve
            real(c_double) :: t
        end function c_curve_end

        function c_curve_length(curve, t0, t1, length) bind(c, name='l1s_curve_length') &
            result(status)
            import :: c_ptr, c_double, c_int
            type(c_ptr), value :: curve
            real(c_double), value :: t0, t1
            real(c_double), intent(out) :: length
            integer(c_int) :: status
        end function c_curve_length
    end interface

contains

    ! A C string of static storage as a Fortran string.
    function from_c_string(p) result(s)
        type(c_ptr), intent(in) :: p
        character(len=:), allocatable :: s
        character(kind=c_char), pointer :: chars(:)
        integer :: i, n
        if (.not. c_associated(p)) then
            s = ''
            return
        end if
        n = int(c_strlen(p))
        call c_f_pointer(p, chars, [n])
        allocate (character(len=n) :: s)
        do i = 1, n
            s(i:i) = chars(i)
        end do
    end function from_c_string

    ! The library's version, "MAJOR.MINOR.PATCH".
    function l1s_version_string() result(s)
        character(len=:), allocatable :: s
        s = from_c_string(c_version_string())
    end function l1s_version_string

    ! A short English sentence for a status.
    function l1s_status_message(status) result(s)
        integer(c_int), intent(in) :: status
        character(len=:), allocatable :: s
        s = from_c_string(c_status_message(status))
    end function l1s_status_message

    ! The default options (order 1, open, local frame, automatic engine).
    subroutine l1s_options_init(options)
        type(l1s_options), intent(out) :: options
        call c_options_init(options)
    end subroutine l1s_options_init

    ! The options to pass on: the caller's, else the defaults.
    subroutine resolve_options(options, opt)
        type(l1s_options), intent(in), optional :: options
        type(l1s_options), intent(out) :: opt
        if (present(options)) then
            opt = options
        else
            call c_options_init(opt)
        end if
    end subroutine resolve_options

    ! With dropped duplicates the library packs its K blocks of points x d at
    ! the front of deriv; move them to their places in deriv(d, n, K). Last
    ! block first and backwards: every value moves up, so none is overwritten
    ! before it is read.
    subroutine spread_blocks(flat, d, n, points, k)
        integer(c_size_t), intent(in) :: d, n, points
        integer(c_int), intent(in) :: k
        real(c_double), intent(inout) :: flat(d * n * k)
        integer(c_size_t) :: e, j
        do j = k, 2, -1
            do e = points * d, 1, -1
                flat((j - 1) * n * d + e) = flat((j - 1) * points * d + e)
            end do
        end do
    end subroutine spread_blocks

    ! Functional data x(n), y(m, n); deriv(m, n, K) receives D^1..D^K.
    function l1s_fit_functional(x, y, deriv, options, report) result(status)
        real(c_double), intent(in) :: x(:), y(:, :)
        real(c_double), intent(inout) :: deriv(:, :, :)
        type(l1s_options), intent(in), optional :: options
        type(l1s_report), intent(out), optional :: report
        integer(c_int) :: status
        type(l1s_options) :: opt
        type(l1s_report) :: rep
        call resolve_options(options, opt)
        rep = l1s_report(0, 0, 0, 0)
        if (opt%order < 1 .or. opt%order > L1S_MAX_ORDER) then
            status = L1S_ERR_ORDER
        else if (size(y, 2) /= size(x) .or. size(deriv, 1) /= size(y, 1) .or. &
                 size(deriv, 2) /= size(x) .or. size(deriv, 3) /= opt%order) then
            status = L1S_ERR_ARG
        else
            status = c_fit_functional(int(size(x), c_size_t), int(size(y, 1), c_size_t), &
                                      x, y, opt, deriv, rep)
        end if
        if (present(report)) report = rep
    end function l1s_fit_functional

    ! A parametric curve through points(d, n). u(n): the parameters, omitted
    ! for chordal ones; u_out(n) receives the parameters used, deriv(d, n, K)
    ! D^1..D^K. With drop_duplicates, report%points leading rows are written.
    function l1s_fit_curve(points, deriv, u, u_out, options, report) result(status)
        real(c_double), intent(in) :: points(:, :)
        real(c_double), intent(inout) :: deriv(:, :, :)
        real(c_double), intent(in), optional :: u(:)
        real(c_double), intent(inout), optional :: u_out(:)
        type(l1s_options), intent(in), optional :: options
        type(l1s_report), intent(out), optional :: report
        integer(c_int) :: status
        type(l1s_options) :: opt
        type(l1s_report) :: rep
        real(c_double), allocatable, target :: u_in(:)
        real(c_double), allocatable :: u_used(:)
        type(c_ptr) :: u_ptr
        integer(c_size_t) :: n, d
        n = size(points, 2, kind=c_size_t)
        d = size(points, 1, kind=c_size_t)
        call resolve_options(options, opt)
        rep = l1s_report(0, 0, 0, 0)
        u_ptr = c_null_ptr
        status = L1S_OK
        if (opt%order < 1 .or. opt%order > L1S_MAX_ORDER) then
            status = L1S_ERR_ORDER
        else if (size(deriv, 1) /= d .or. size(deriv, 2) /= n .or. &
                 size(deriv, 3) /= opt%order) then
            status = L1S_ERR_ARG
        end if
        if (present(u)) then
            if (size(u) /= n) status = L1S_ERR_ARG
        end if
        if (present(u_out)) then
            if (size(u_out) /= n) status = L1S_ERR_ARG
        end if
        if (status == L1S_OK) then
            ! A contiguous copy, so that the C pointer sees the caller's values
            ! whatever the stride of u.
            if (present(u)) then
                allocate (u_in(max(n, 1_c_size_t)))
                u_in(1:n) = u
                u_ptr = c_loc(u_in(1))
            end if
            allocate (u_used(max(n, 1_c_size_t)))
            status = c_fit_curve(n, d, points, u_ptr, opt, u_used, deriv, rep)
            if (status == L1S_OK) then
                if (rep%points < n) call spread_blocks(deriv, d, n, rep%points, opt%order)
                if (present(u_out)) u_out(1:rep%points) = u_used(1:rep%points)
            end if
        end if
        if (present(report)) report = rep
    end function l1s_fit_curve

    ! Fits points(d, n) like l1s_fit_curve and builds the curve.
    function l1s_curve_fit(curve, points, u, options, report) result(status)
        type(l1s_curve), intent(inout) :: curve
        real(c_double), intent(in) :: points(:, :)
        real(c_double), intent(in), optional :: u(:)
        type(l1s_options), intent(in), optional :: options
        type(l1s_report), intent(out), optional :: report
        integer(c_int) :: status
        type(l1s_options) :: opt
        type(l1s_report) :: rep
        real(c_double), allocatable, target :: u_in(:)
        type(c_ptr) :: u_ptr
        call l1s_curve_free(curve)
        call resolve_options(options, opt)
        rep = l1s_report(0, 0, 0, 0)
        u_ptr = c_null_ptr
        status = L1S_OK
        if (present(u)) then
            if (size(u) /= size(points, 2)) then
                status = L1S_ERR_ARG
            else
                allocate (u_in(max(size(u), 1)))
                u_in(1:size(u)) = u
                u_ptr = c_loc(u_in(1))
            end if
        end if
        if (status == L1S_OK) then
            status = c_curve_fit(curve%handle, size(points, 2, kind=c_size_t), &
                                 size(points, 1, kind=c_size_t), points, u_ptr, opt, rep)
        end if
        if (present(report)) report = rep
    end function l1s_curve_fit

    ! Fits functional data x(n), y(m, n) and builds the curve x -> y.
    function l1s_curve_fit_functional(curve, x, y, options, report) result(status)
        type(l1s_curve), intent(inout) :: curve
        real(c_double), intent(in) :: x(:), y(:, :)
        type(l1s_options), intent(in), optional :: options
        type(l1s_report), intent(out), optional :: report
        integer(c_int) :: status
        type(l1s_options) :: opt
        type(l1s_report) :: rep
        call l1s_curve_free(curve)
        call resolve_options(options, opt)
        rep = l1s_report(0, 0, 0, 0)
        if (size(y, 2) /= size(x)) then
            status = L1S_ERR_ARG
        else
            status = c_curve_fit_functional(curve%handle, size(x, kind=c_size_t), &
                                            size(y, 1, kind=c_size_t), x, y, opt, rep)
        end if
        if (present(report)) report = rep
    end function l1s_curve_fit_functional

    ! Frees the curve (if any) and leaves it empty.
    subroutine l1s_curve_free(curve)
        type(l1s_curve), intent(inout) :: curve
        if (c_associated(curve%handle)) call c_curve_free(curve%handle)
        curve%handle = c_null_ptr
    end subroutine l1s_curve_free

    ! Position and derivatives 1..nderiv at t(count): out(d, 0:nderiv, count).
    function l1s_curve_eval(curve, t, nderiv, out, bad_index) result(status)
        type(l1s_curve), intent(in) :: curve
        real(c_double), intent(in) :: t(:)
        integer(c_int), intent(in) :: nderiv
        real(c_double), intent(inout) :: out(:, :, :)
        integer(c_size_t), intent(out), optional :: bad_index
        integer(c_int) :: status
        integer(c_size_t) :: bad
        bad = 0
        if (.not. c_associated(curve%handle)) then
            status = L1S_ERR_NULL
        else if (size(out, 1) /= c_curve_dim(curve%handle) .or. &
                 size(out, 2) /= nderiv + 1 .or. size(out, 3) /= size(t)) then
            status = L1S_ERR_ARG
        else
            status = c_curve_eval(curve%handle, size(t, kind=c_size_t), t, nderiv, out, bad)
        end if
        if (present(bad_index)) bad_index = bad
    end function l1s_curve_eval

    ! Accessors; an empty curve gives 0.
    function l1s_curve_knots(curve) result(n)
        type(l1s_curve), intent(in) :: curve
        integer(c_size_t) :: n
        n = 0
        if (c_associated(curve%handle)) n = c_curve_size(curve%handle)
    end function l1s_curve_knots

    function l1s_curve_dim(curve) result(n)
        type(l1s_curve), intent(in) :: curve
        integer(c_size_t) :: n
        n = 0
        if (c_associated(curve%handle)) n = c_curve_dim(curve%handle)
    end function l1s_curve_dim

    function l1s_curve_order(curve) result(k)
        type(l1s_curve), intent(in) :: curve
        integer(c_int) :: k
        k = 0
        if (c_associated(curve%handle)) k = c_curve_order(curve%handle)
    end function l1s_curve_order

    function l1s_curve_closed(curve) result(closed)
        type(l1s_curve), intent(in) :: curve
        logical :: closed
        closed = .false.
        if (c_associated(curve%handle)) closed = c_curve_closed(curve%handle) /= 0
    end function l1s_curve_closed

    ! Parameter domain [start, end]; closed: end = start + period.
    function l1s_curve_start(curve) result(t)
        type(l1s_curve), intent(in) :: curve
        real(c_double) :: t
        t = 0
        if (c_associated(curve%handle)) t = c_curve_start(curve%handle)
    end function l1s_curve_start

    function l1s_curve_end(curve) result(t)
        type(l1s_curve), intent(in) :: curve
        real(c_double) :: t
        t = 0
        if (c_associated(curve%handle)) t = c_curve_end(curve%handle)
    end function l1s_curve_end

    ! Arc length between t0 <= t1.
    function l1s_curve_length(curve, t0, t1, length) result(status)
        type(l1s_curve), intent(in) :: curve
        real(c_double), intent(in) :: t0, t1
        real(c_double), intent(out) :: length
        integer(c_int) :: status
        length = 0
        if (.not. c_associated(curve%handle)) then
            status = L1S_ERR_NULL
        else
            status = c_curve_length(curve%handle, t0, t1, length)
        end if
    end function l1s_curve_length

end module l1spline
