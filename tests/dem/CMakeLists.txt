creepdem_add_test(NAME dem_unit_test SOURCES linear_model_test.cpp packing_io_test.cpp rng_test.cpp load_split_test.cpp
                  LIBS creepdem::dem LABELS unit)
creepdem_add_test(NAME dem_verification_test SOURCES verification_test.cpp
                  LIBS creepdem::dem LABELS verification)
creepdem_add_test(NAME dem_bonded_test SOURCES bonded_test.cpp
                  LIBS creepdem::dem LABELS verification)
creepdem_add_test(NAME dem_property_test SOURCES property_test.cpp
                  LIBS creepdem::dem LABELS property)
creepdem_add_test(NAME dem_checkpoint_h5_test SOURCES checkpoint_h5_test.cpp
                  LIBS creepdem::dem creepdem::io LABELS property)
creepdem_add_test(NAME dem_parallel_bond_test SOURCES parallel_bond_test.cpp
                  LIBS creepdem::dem LABELS unit verification)
creepdem_add_test(NAME dem_periodic_test SOURCES periodic_test.cpp
                  LIBS creepdem::dem LABELS verification property)
creepdem_add_test(NAME dem_viscous_bond_test SOURCES viscous_bond_test.cpp
                  LIBS creepdem::dem LABELS unit verification)
creepdem_add_test(NAME dem_parts_test SOURCES parts_test.cpp
                  LIBS creepdem::dem LABELS unit verification)
