dmiasim_test(model_compile_test SOURCES model_test.cc DEPS dmiasim::model)
