# Transport study tests (feed inlet, edge statistics, occupancy, trend).
