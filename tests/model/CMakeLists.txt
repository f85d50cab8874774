# Model file suite: writer <-> loader round trip, corruption table, truncation and byte flips.
t2mx_add_test(model_test
  SOURCES model_round_trip_test.cc model_corruption_test.cc
  LIBS t2mx_model t2mx_model_writer)
