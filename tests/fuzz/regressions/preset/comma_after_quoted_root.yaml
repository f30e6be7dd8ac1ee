"quoted",
