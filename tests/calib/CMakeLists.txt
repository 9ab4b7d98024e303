cgw_add_unit_test(calib_misalignment_test SOURCES misalignment_test.cpp LIBS cgw::calib)
cgw_add_unit_test(calib_paper_method_test SOURCES paper_method_test.cpp LIBS cgw::calib)
cgw_add_unit_test(calib_plane_fit_test SOURCES plane_fit_test.cpp LIBS cgw::calib)
