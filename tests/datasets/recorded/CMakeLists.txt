leash_add_test(test_recorded SOURCES test_sigmf.cc DEPS leash::recorded)
