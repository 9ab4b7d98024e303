cgw_add_unit_test(calib_misalignment_test SOURCES misalignment_test.cpp LIBS cgw::calib)
