! SPDX-License-Identifier: BSD-3-Clause
! The layout of the module's bind(c) types, printed as layout.c prints the
! header's structs: a field added to the header and not to the module, or a
! kind that drifts, shows as a difference. (c_sizeof is Fortran 2008: this
! test program is not held to -std=f2003, the module is.)
program layout
    use, intrinsic :: iso_c_binding, only: c_intptr_t, c_loc, c_ptr, c_sizeof
    use l1spline
    implicit none
    type(l1s_options), target :: o
    type(l1s_report), target :: r

    print '(a,i0)', 'l1s_options,', c_sizeof(o)
    call field('l1s_options.struct_size', c_loc(o), c_loc(o%struct_size))
    call field('l1s_options.order', c_loc(o), c_loc(o%order))
    call field('l1s_options.closed', c_loc(o), c_loc(o%closed))
    call field('l1s_options.frame', c_loc(o), c_loc(o%frame))
    call field('l1s_options.drop_duplicates', c_loc(o), c_loc(o%drop_duplicates))
    call field('l1s_options.engine', c_loc(o), c_loc(o%engine))
    call field('l1s_options.threads', c_loc(o), c_loc(o%threads))
    call field('l1s_options.chunk', c_loc(o), c_loc(o%chunk))
    call field('l1s_options.pin', c_loc(o), c_loc(o%pin))
    call field('l1s_options.param', c_loc(o), c_loc(o%param))
    call field('l1s_options.corner_angle', c_loc(o), c_loc(o%corner_angle))
    call field('l1s_options.gaps', c_loc(o), c_loc(o%gaps))
    call field('l1s_options.gap_distance', c_loc(o), c_loc(o%gap_distance))
    print '(a,i0)', 'l1s_report,', c_sizeof(r)
    call field('l1s_report.index', c_loc(r), c_loc(r%index))
    call field('l1s_report.column', c_loc(r), c_loc(r%column))
    call field('l1s_report.points', c_loc(r), c_loc(r%points))
    call field('l1s_report.dropped', c_loc(r), c_loc(r%dropped))

contains

    subroutine field(name, base, at)
        character(len=*), intent(in) :: name
        type(c_ptr), intent(in) :: base, at
        print '(a,a,i0)', name, ',', transfer(at, 0_c_intptr_t) - transfer(base, 0_c_intptr_t)
    end subroutine field

end program layout
