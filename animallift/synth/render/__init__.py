"""CPU renderer: textured mesh + explicit strands."""
