camera { location 0 }
